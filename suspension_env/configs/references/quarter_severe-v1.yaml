# The classical references tuned for task quarter_severe-v1 (configs/envs/quarter_severe.yaml)
# on training episodes, never the held-out ones. Written by `suspension-env tune ... --ship`: each entry's
# command regenerates it; do not edit by hand. `evaluate` and `benchmark` build these controllers on the
# task's env; `textbook:<name>` is the untuned design.
task: quarter_severe-v1
config_sha256: cc77199ad1992d8d4f33a80e8ef5bd509ca204e95d21be18cecebd3071a44bfd
references:
  groundhook:
    kwargs:
      zeta_ground: 0.0
      passive_share: 1.35698
    tuning_return: -50871.304
    textbook_return: -66671.694
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 25
    command: suspension-env tune --task quarter_severe-v1 --controller groundhook
      --trials 25 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  hybrid:
    kwargs:
      alpha: 0.786326
      zeta_sky: 0.770581
      zeta_ground: 0.0508195
      passive_share: 0.635316
    tuning_return: -40970.351
    textbook_return: -45808.731
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 25
    command: suspension-env tune --task quarter_severe-v1 --controller hybrid --trials
      25 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  lqr:
    kwargs:
      reward:
        tire_load: 18.9636
        travel: 59.6541
        effort: 0.0
    tuning_return: -40007.316
    textbook_return: -43477.916
    tuning_episodes:
      first_seed: 1000000
      episodes: 48
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 40
    command: suspension-env tune --task quarter_severe-v1 --controller lqr --trials
      40 --episodes 48 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
  mpc_rt:
    kwargs:
      lqr_reward:
        tire_load: 8.72956
        travel: 88.0494
        effort: 0.00935194
      horizon: 5
      samples: 16
      noise: 0.834222
      noise_correlation: 0.449688
      temperature: 0.260681
      terminal: 1.44
      terminal_cost: design
    tuning_return: -42929.215
    textbook_return: -47067.251
    tuning_episodes:
      first_seed: 1000000
      episodes: 32
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 3
    polish:
      rounds: 8
      converged: true
      moves: every
      tol: 0.0001
    started_from:
      lqr_reward:
        tire_load: 9.60252
        travel: 85.9019
        effort: 0.0070848
      horizon: 4
      samples: 12
      noise: 0.917644
      noise_correlation: 0.61
      temperature: 0.273715
      terminal: 1.44
      terminal_cost: design
    fixed:
      samples: 16
    command: suspension-env tune --task quarter_severe-v1 --controller mpc_rt --trials
      3 --episodes 32 --tuning-seed 1000000 --seed 0 --polish 30 --polish-moves every
      --polish-tol 0.0001 --from-shipped --fix samples=16 --ship
    date: '2026-12-25'
  skyhook:
    kwargs:
      zeta_sky: 0.573524
      passive_share: 0.683221
    tuning_return: -40683.64
    textbook_return: -41659.222
    tuning_episodes:
      first_seed: 1000000
      episodes: 64
    sampler:
      name: optuna.samplers.TPESampler
      seed: 0
      multivariate: true
    trials: 60
    command: suspension-env tune --task quarter_severe-v1 --controller skyhook --trials
      60 --episodes 64 --tuning-seed 1000000 --seed 0 --ship
    date: '2026-12-24'
