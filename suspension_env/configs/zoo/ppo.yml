# RL Zoo (rl_zoo3) hyperparameters for PPO on the suspension envs: the Zoo's own format (top-level keys
# are env ids). Each entry trains what the named configs/train file trains; keep the two in step
# (tests/agents/test_zoo.py compares them).
#
#   suspension_env/QuarterCar-v0  mirrors configs/train/quarter_active.yaml
#   suspension_env/HalfCar-v0     mirrors configs/train/half_active.yaml
#   suspension_env/FullCar-v0     mirrors configs/train/full_active.yaml
#
# What the Zoo takes on its command line instead (our configs set them in the file):
#   seed 0                              --seed 0
#   torch_threads 1                     --num-threads 1
#   eval every 40960 steps, 8 episodes  --eval-freq 40960 --eval-episodes 8
#   checkpoint every 40960 steps        --save-freq 40960
#   device cpu                          --device cpu
# Differences that remain: the Zoo steps n_envs single envs in a DummyVecEnv (our trainer runs the
# native batched vector env: same episodes and seeding, env i seeded seed + i, but slower per step),
# its periodic evaluation env is seeded with the training seed (ours uses held-out seeds, re-seeded at
# every evaluation), and it runs no final comparison against the baselines (evaluate the saved zip with
# `suspension-env evaluate` or suspension_env.evaluation.evaluate).
#
# callback suspension_env.agents.zoo.RolloutWithinBudget: a run whose one rollout (n_steps x n_envs) is larger than
# -n is refused before its first step; under -optimize, where the Zoo's sampler draws n_steps up
# to 4096 (x n_envs 16 = 65 536 steps), such a trial is pruned, so -n bounds every trial.
#
# --env-kwargs REPLACES env_kwargs below (it does not merge): repeat the config name when adding keys,
# e.g. --env-kwargs config:"'half_class_c'" episode_duration:5.0

suspension_env/QuarterCar-v0:
  env_kwargs: {config: quarter_class_c}   # configs/envs/quarter_class_c.yaml (= the env's defaults)
  n_envs: 16
  n_timesteps: 1000000
  policy: MlpPolicy
  callback: suspension_env.agents.zoo.RolloutWithinBudget  # -n bounds every run (see the top of the file)
  normalize: true                         # observations and rewards (VecNormalize, gamma = the algorithm's)
  n_steps: 256
  batch_size: 512
  n_epochs: 10
  learning_rate: 0.0003
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.0
  clip_range: 0.2
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.Tanh)"

suspension_env/HalfCar-v0:
  env_kwargs: {config: half_class_c}      # configs/envs/half_class_c.yaml
  n_envs: 16
  n_timesteps: 3000000
  policy: MlpPolicy
  callback: suspension_env.agents.zoo.RolloutWithinBudget  # -n bounds every run (see the top of the file)
  normalize: true
  n_steps: 256
  batch_size: 512
  n_epochs: 10
  learning_rate: 0.0003
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.0
  clip_range: 0.2
  # log_std_init -1: start with exploration noise of std 0.37 (in action units)
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.Tanh, log_std_init=-1.0)"

suspension_env/FullCar-v0:
  env_kwargs: {config: full_class_c}      # configs/envs/full_class_c.yaml
  n_envs: 16
  n_timesteps: 3000000
  policy: MlpPolicy
  callback: suspension_env.agents.zoo.RolloutWithinBudget  # -n bounds every run (see the top of the file)
  normalize: true
  n_steps: 256
  batch_size: 512
  n_epochs: 10
  learning_rate: 0.0003
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.0
  clip_range: 0.2
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.Tanh, log_std_init=-1.0)"
