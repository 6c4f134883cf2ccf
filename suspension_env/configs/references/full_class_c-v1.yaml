# The classical references tuned for task full_class_c-v1 (configs/envs/full_class_c.yaml)
# on training episodes, never the held-out ones. Written by `suspension-env tune ... --ship`: each entry's
# command regenerates it; do not edit by hand. `evaluate` and `benchmark` build these controllers on the
# task's env; `textbook:<name>` is the untuned design.
task: full_class_c-v1
config_sha256: 79aab70c81d4e6f32d0dff85fa6affad5c7ec92b59c53a7629161c0386792076
references:
  groundhook:
    kwargs:
      zeta_ground: 0.0
      passive_share: 1.16939
    tuning_return: -1058.168
    textbook_return: -1173.723
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 25
    command: suspension-env tune --task full_class_c-v1 --controller groundhook --trials
      25 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  hybrid:
    kwargs:
      alpha: 0.860717
      zeta_sky: 0.348811
      zeta_ground: 0.0372846
      passive_share: 0.891077
    tuning_return: -969.441
    textbook_return: -1025.581
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 25
    command: suspension-env tune --task full_class_c-v1 --controller hybrid --trials
      25 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  lqr:
    kwargs:
      reward:
        tire_load: 3.09792
        travel: 4.63056
        effort: 0.0669805
    tuning_return: -770.511
    textbook_return: -771.967
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 40
    command: suspension-env tune --task full_class_c-v1 --controller lqr --trials
      40 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  lqr_wheelbase:
    kwargs:
      reward:
        tire_load: 3.075
        travel: 4.47421
        effort: 0.0745257
    tuning_return: -576.093
    textbook_return: -576.914
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 40
    command: suspension-env tune --task full_class_c-v1 --controller lqr_wheelbase
      --trials 40 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  mpc_rt:
    kwargs:
      lqr_reward:
        tire_load: 3.09792
        travel: 4.63056
        effort: 0.0669805
    tuning_return: -761.018
    textbook_return: -762.583
    tuning_episodes:
      first_seed: 1000000
      episodes: 16
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 0
    inherited: the base lqr's tuned design weights; the other parameters are the defaults,
      not searched
    command: suspension-env tune --task full_class_c-v1 --controller mpc_rt --inherit
      --episodes 16 --tuning-seed 1000000 --ship
    date: '2026-12-24'
  skyhook:
    kwargs:
      zeta_sky: 0.298739
      passive_share: 0.893841
    tuning_return: -969.586
    textbook_return: -1099.316
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 25
    command: suspension-env tune --task full_class_c-v1 --controller skyhook --trials
      25 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
