# The classical references tuned for task half_class_c-v1 (configs/envs/half_class_c.yaml)
# on training episodes, never the held-out ones. Written by `suspension-env tune ... --ship`: each entry's
# command regenerates it; do not edit by hand. `evaluate` and `benchmark` build these controllers on the
# task's env; `textbook:<name>` is the untuned design.
task: half_class_c-v1
config_sha256: fcab7c72b2b6a930fc11bfe8a7031db0f954204b028a476ed90d88e6865e598e
references:
  groundhook:
    kwargs:
      zeta_ground: 0.0
      passive_share: 1.26768
    tuning_return: -1115.039
    textbook_return: -1241.137
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 25
    command: suspension-env tune --task half_class_c-v1 --controller groundhook --trials
      25 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  hybrid:
    kwargs:
      alpha: 0.725597
      zeta_sky: 0.672061
      zeta_ground: 0.0148908
      passive_share: 1.00963
    tuning_return: -1014.229
    textbook_return: -1078.05
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 25
    command: suspension-env tune --task half_class_c-v1 --controller hybrid --trials
      25 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  lqr:
    kwargs:
      reward:
        tire_load: 4.32312
        travel: 1.83656
        effort: 0.0358851
    tuning_return: -802.915
    textbook_return: -805.806
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 40
    command: suspension-env tune --task half_class_c-v1 --controller lqr --trials
      40 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  lqr_wheelbase:
    kwargs:
      reward:
        tire_load: 5.10339
        travel: 1.60334
        effort: 0.0563722
    tuning_return: -612.883
    textbook_return: -613.895
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 40
    command: suspension-env tune --task half_class_c-v1 --controller lqr_wheelbase
      --trials 40 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  mpc_rt:
    kwargs:
      lqr_reward:
        tire_load: 4.32312
        travel: 1.83656
        effort: 0.0358851
    tuning_return: -789.771
    textbook_return: -792.941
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
    command: suspension-env tune --task half_class_c-v1 --controller mpc_rt --inherit
      --episodes 16 --tuning-seed 1000000 --ship
    date: '2026-12-24'
  skyhook:
    kwargs:
      zeta_sky: 0.496859
      passive_share: 1.03528
    tuning_return: -1014.247
    textbook_return: -1204.794
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 25
    command: suspension-env tune --task half_class_c-v1 --controller skyhook --trials
      25 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
