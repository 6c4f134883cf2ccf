# SAC on the default quarter-car task (off-policy: replay buffer checkpointed with the model).
# Wall clock: no shipped run measures it (benchmarks/training_cost.py lists it without numbers); expect it over a
# minute: SAC's gradient step per environment step is far slower per step than PPO's batches.
env_id: suspension_env/QuarterCar-v0
env: {}
algorithm: SAC
hyperparameters:
  buffer_size: 200000
  batch_size: 256
  learning_rate: 0.0003
  gamma: 0.99
  learning_starts: 2000
  train_freq: 1
  gradient_steps: 1
net_arch: [64, 64]
activation: relu
num_envs: 4
timesteps: 100000
seed: 0
normalize: {observation: true, reward: false}
eval: {frequency: 20000, episodes: 8, seed: 10000, final_policies: [passive, skyhook, lqr], final_episodes: 16, final_seed: 100000}
checkpoint_frequency: 20000
torch_threads: 1
