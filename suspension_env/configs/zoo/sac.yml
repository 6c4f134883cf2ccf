# RL Zoo (rl_zoo3) hyperparameters for SAC on the suspension envs: the Zoo's own format (top-level keys
# are env ids). Keep in step with configs/train (tests/agents/test_zoo.py compares them).
#
#   suspension_env/QuarterCar-v0  mirrors configs/train/quarter_active_sac.yaml
#   suspension_env/HalfCar-v0     no SAC config in configs/train: quarter_active_sac.yaml's algorithm
#                                 settings on half_active.yaml's env (half_class_c), n_timesteps scaled
#                                 x3 as half_active.yaml scales quarter_active.yaml's
#   suspension_env/FullCar-v0     likewise, on full_active.yaml's env (full_class_c)
# (half_active/full_active's log_std_init -1 is PPO's initial exploration; SAC's actor predicts its own
# log std, so it is not carried over.)
#
# What the Zoo takes on its command line instead (our configs set them in the file):
#   seed 0                              --seed 0
#   torch_threads 1                     --num-threads 1
#   eval every 20000 steps, 8 episodes  --eval-freq 20000 --eval-episodes 8
#   checkpoint every 20000 steps        --save-freq 20000 --save-replay-buffer
#   device cpu                          --device cpu
# The Zoo steps n_envs single envs in a DummyVecEnv (our trainer: the native batched vector env; same
# episodes and seeding, slower per step).
#
# callback suspension_env.agents.zoo.RolloutWithinBudget: a run whose one rollout (train_freq x n_envs) is larger
# than -n is refused before its first step (under -optimize: the trial is pruned), so -n bounds
# every trial.
#
# --env-kwargs REPLACES env_kwargs below (it does not merge): repeat the config name when adding keys,
# e.g. --env-kwargs config:"'half_class_c'" episode_duration:5.0

suspension_env/QuarterCar-v0:
  env_kwargs: {}                          # the env's defaults (= configs/envs/quarter_class_c.yaml)
  n_envs: 4
  n_timesteps: 100000
  policy: MlpPolicy
  callback: suspension_env.agents.zoo.RolloutWithinBudget  # -n bounds every run (see the top of the file)
  normalize: "{'norm_obs': True, 'norm_reward': False}"
  buffer_size: 200000
  batch_size: 256
  learning_rate: 0.0003
  gamma: 0.99
  learning_starts: 2000
  train_freq: 1
  gradient_steps: 1
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"

suspension_env/HalfCar-v0:
  env_kwargs: {config: half_class_c}      # configs/envs/half_class_c.yaml
  n_envs: 4
  n_timesteps: 300000
  policy: MlpPolicy
  callback: suspension_env.agents.zoo.RolloutWithinBudget  # -n bounds every run (see the top of the file)
  normalize: "{'norm_obs': True, 'norm_reward': False}"
  buffer_size: 200000
  batch_size: 256
  learning_rate: 0.0003
  gamma: 0.99
  learning_starts: 2000
  train_freq: 1
  gradient_steps: 1
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"

suspension_env/FullCar-v0:
  env_kwargs: {config: full_class_c}      # configs/envs/full_class_c.yaml
  n_envs: 4
  n_timesteps: 300000
  policy: MlpPolicy
  callback: suspension_env.agents.zoo.RolloutWithinBudget  # -n bounds every run (see the top of the file)
  normalize: "{'norm_obs': True, 'norm_reward': False}"
  buffer_size: 200000
  batch_size: 256
  learning_rate: 0.0003
  gamma: 0.99
  learning_starts: 2000
  train_freq: 1
  gradient_steps: 1
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"
