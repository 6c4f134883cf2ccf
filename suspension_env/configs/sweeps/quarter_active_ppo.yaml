# PPO on the default quarter-car task (configs/train/quarter_active.yaml): learning rate, entropy
# coefficient and network width, each configuration trained on three seeds (the table gives the spread).
# `suspension-env sweep --config quarter_active_ppo` runs it on an embedded Ray; the README has its results.
base: quarter_active
timesteps: 491520            # 12 periodic evaluations (every 40960 steps) per trial; the base trains 1e6
search_space:
  hyperparameters.learning_rate: {loguniform: [1.0e-4, 1.0e-3]}
  hyperparameters.ent_coef: {uniform: [0.0, 0.01]}
  net_arch: {choice: [[32, 32], [64, 64], [128, 128]]}
  seed: {grid: [0, 1, 2]}
metric: eval_return          # the periodic evaluation's mean return on the config's evaluation seeds (10000, 10001, ...; outside every task's held-out block)
mode: max
search: optuna               # TPE through ray.tune.search.optuna.OptunaSearch
scheduler: {asha: {grace_period: 4, reduction_factor: 2}}   # time in periodic evaluations: the worse
                             # half of the trials stop after their 4th, the worse half of the rest after the 8th
num_samples: 4               # configurations (x 3 seeds = 12 trials)
max_concurrent: 2
cpus_per_trial: 1
max_failures: 2
