# PPO on the default quarter-car task: learning rate, entropy coefficient and network width, each
# configuration trained on three seeds (the table gives the spread). The trials train FastPPO
# (configs/train/quarter_active_fast.yaml: SB3's PPO with its rollout one batch of 64 cars, issue 25);
# before, they trained SB3's PPO on 16 cars (configs/train/quarter_active.yaml, 491 520 steps a trial, 12
# evaluations every 40 960). `suspension-env sweep --config quarter_active_ppo` runs it on an embedded Ray;
# docs/training.md has its results and benchmarks/time_to_policy.py (c) its wall clock against the SB3 sweep.
base: quarter_active_fast
set:
  eval.frequency: 32768      # 12 periodic evaluations per trial: ASHA's clock
  checkpoint_frequency: 32768
timesteps: 393216            # 12 x 32768; the base trains 1 M (FastPPO matched the shipped PPO's return at 262 k)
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
