# The classical references tuned for task quarter_preview-v1 (configs/envs/quarter_preview.yaml)
# on training episodes, never the held-out ones. Written by `suspension-env tune ... --ship`: each entry's
# command regenerates it; do not edit by hand. `evaluate` and `benchmark` build these controllers on the
# task's env; `textbook:<name>` is the untuned design.
task: quarter_preview-v1
config_sha256: d0ea61b14a90d117cbdeff3271efcef191729318efebdf9e782f379d98ed2468
references:
  groundhook:
    kwargs:
      zeta_ground: 0.0
      passive_share: 0.881248
    tuning_return: -2845.864
    textbook_return: -3138.043
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 25
    command: suspension-env tune --task quarter_preview-v1 --controller groundhook
      --trials 25 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  hybrid:
    kwargs:
      alpha: 0.963663
      zeta_sky: 0.239256
      zeta_ground: 0.689076
      passive_share: 0.718342
    tuning_return: -2770.156
    textbook_return: -2818.972
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 25
    command: suspension-env tune --task quarter_preview-v1 --controller hybrid --trials
      25 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  lqr:
    kwargs:
      reward:
        tire_load: 40.9756
        travel: 8.2
        effort: 0.0
    tuning_return: -2631.708
    textbook_return: -2632.15
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 40
    command: suspension-env tune --task quarter_preview-v1 --controller lqr --trials
      40 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  lqr_preview:
    kwargs:
      reward:
        tire_load: 40.0
        travel: 6.36364
        effort: 0.0
    tuning_return: -1342.46
    textbook_return: -1343.126
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 40
    command: suspension-env tune --task quarter_preview-v1 --controller lqr_preview
      --trials 40 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  mpc_rt:
    kwargs:
      lqr_reward:
        tire_load: 40.9756
        travel: 8.2
        effort: 0.0
    tuning_return: -2574.042
    textbook_return: -2574.145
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
    command: suspension-env tune --task quarter_preview-v1 --controller mpc_rt --inherit
      --episodes 16 --tuning-seed 1000000 --ship
    date: '2026-12-24'
  skyhook:
    kwargs:
      zeta_sky: 0.221639
      passive_share: 0.800282
    tuning_return: -2769.772
    textbook_return: -3057.577
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 25
    command: suspension-env tune --task quarter_preview-v1 --controller skyhook --trials
      25 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
