# The classical references tuned for task quarter_semi_active-v1 (configs/envs/quarter_semi_active.yaml)
# on training episodes, never the held-out ones. Written by `suspension-env tune ... --ship`: each entry's
# command regenerates it; do not edit by hand. `evaluate` and `benchmark` build these controllers on the
# task's env; `textbook:<name>` is the untuned design.
task: quarter_semi_active-v1
config_sha256: 63a7372b95cf259c530c66efea9f7def5525b02bb8b5e412da0968e6ab2c65bf
references:
  groundhook:
    kwargs:
      zeta_ground: 0.444471
      law: continuous
    tuning_return: -3733.459
    textbook_return: -5758.897
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 25
    command: suspension-env tune --task quarter_semi_active-v1 --controller groundhook
      --trials 25 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  hybrid:
    kwargs:
      alpha: 0.601262
      zeta_sky: 0.86766
      zeta_ground: 0.469351
      law: continuous
    tuning_return: -2863.755
    textbook_return: -4981.703
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 25
    command: suspension-env tune --task quarter_semi_active-v1 --controller hybrid
      --trials 25 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  lookahead:
    kwargs:
      candidates: 23
    tuning_return: -2533.632
    textbook_return: -2534.303
    tuning_episodes:
      first_seed: 1000000
      episodes: 8
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 6
    command: suspension-env tune --task quarter_semi_active-v1 --controller lookahead
      --trials 6 --episodes 8 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  lqr:
    kwargs:
      reward:
        tire_load: 42.0
        travel: 10.3024
        effort: 0.1
    tuning_return: -2690.201
    textbook_return: -2692.1
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 40
    command: suspension-env tune --task quarter_semi_active-v1 --controller lqr --trials
      40 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  skyhook:
    kwargs:
      zeta_sky: 4.01551
      law: continuous
    tuning_return: -4111.98
    textbook_return: -5337.927
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 25
    command: suspension-env tune --task quarter_semi_active-v1 --controller skyhook
      --trials 25 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
