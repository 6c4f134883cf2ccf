# RL Zoo (rl_zoo3) hyperparameters for TD3 on the suspension envs: the Zoo's own format (top-level keys
# are env ids).
#
# configs/train has no TD3 config: every entry is derived from the nearest off-policy one,
# configs/train/quarter_active_sac.yaml (buffer, batch, learning rate, gamma, learning_starts,
# train_freq, gradient_steps, n_envs, observation-only normalization, a [64, 64] ReLU network), with
# TD3's own defaults otherwise (policy_delay 2, target_policy_noise 0.2, target_noise_clip 0.5) and
# Gaussian exploration noise of std 0.1 in action units (the train configs' `action_noise: 0.1`,
# as in the TD3 pilot runs). The env of each entry is its PPO config's:
#
#   suspension_env/QuarterCar-v0  env of configs/train/quarter_active.yaml (quarter_class_c)
#   suspension_env/HalfCar-v0     env of configs/train/half_active.yaml (half_class_c), n_timesteps x3
#   suspension_env/FullCar-v0     env of configs/train/full_active.yaml (full_class_c), n_timesteps x3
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
  env_kwargs: {config: quarter_class_c}   # configs/envs/quarter_class_c.yaml (= the env's defaults)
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
  noise_type: normal
  noise_std: 0.1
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
  noise_type: normal
  noise_std: 0.1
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
  noise_type: normal
  noise_std: 0.1
  policy_kwargs: "dict(net_arch=[64, 64], activation_fn=nn.ReLU)"
