# The classical references tuned for task quarter_course-v1 (configs/envs/quarter_course.yaml)
# on training episodes, never the held-out ones. Written by `suspension-env tune ... --ship`: each entry's
# command regenerates it; do not edit by hand. `evaluate` and `benchmark` build these controllers on the
# task's env; `textbook:<name>` is the untuned design.
task: quarter_course-v1
config_sha256: 024f35cd9020353aff8df55addef420addf04d845d58c21ed7639b837d446fa8
references:
  groundhook:
    kwargs:
      zeta_ground: 0.0
      passive_share: 0.918748
    tuning_return: -10145.305
    textbook_return: -10777.039
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 25
    command: suspension-env tune --task quarter_course-v1 --controller groundhook
      --trials 25 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  hybrid:
    kwargs:
      alpha: 0.963663
      zeta_sky: 0.287107
      zeta_ground: 0.57423
      passive_share: 0.718342
    tuning_return: -9893.932
    textbook_return: -10077.0
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 25
    command: suspension-env tune --task quarter_course-v1 --controller hybrid --trials
      25 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  lqr:
    kwargs:
      reward:
        tire_load: 3.07326
        travel: 84.7384
        effort: 31.6442
    tuning_return: -9843.551
    textbook_return: -10135.967
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 40
    command: suspension-env tune --task quarter_course-v1 --controller lqr --trials
      40 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  mpc_rt:
    kwargs:
      lqr_reward:
        tire_load: 7.7929
        travel: 175.714
        effort: 2.53953
      horizon: 6
      samples: 16
      noise: 0.3
      noise_correlation: 0.687187
      temperature: 0.0573921
      terminal: 0.578704
      terminal_cost: reward
    tuning_return: -9091.289
    textbook_return: -9491.822
    tuning_episodes:
      first_seed: 1000000
      episodes: 32
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 3
    polish:
      rounds: 11
      converged: true
      moves: every
      tol: 0.0001
    started_from:
      lqr_reward:
        tire_load: 3.22692
        travel: 159.74
        effort: 10.5976
      horizon: 6
      samples: 9
      noise: 0.3
      noise_correlation: 0.5625
      temperature: 0.0631313
      terminal: 0.578704
      terminal_cost: reward
    fixed:
      samples: 16
    command: suspension-env tune --task quarter_course-v1 --controller mpc_rt --trials
      3 --episodes 32 --tuning-seed 1000000 --seed 0 --polish 30 --polish-moves every
      --polish-tol 0.0001 --from-shipped --fix samples=16 --ship
    date: '2026-12-25'
  skyhook:
    kwargs:
      zeta_sky: 0.366169
      passive_share: 0.776347
    tuning_return: -9881.697
    textbook_return: -10292.779
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 25
    command: suspension-env tune --task quarter_course-v1 --controller skyhook --trials
      25 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
