# The default agent's PPO (configs/train/quarter_active.yaml, the same hyperparameters) on the state
# observation (configs/envs/quarter_class_c_state.yaml): the information the LQR has, so that the policy's
# comfort and travel can be held against the LQR's on equal terms (issue 11's travel target). The sensors
# policy of the default task lands on a comfort-travel front about 6.6 % above the LQR's travel.
# Wall clock: over issue 25's one minute on this 2-core machine (benchmarks/training_cost.py prints the shipped runs'
# seconds): 1 M PPO steps on the state observation; SB3 PPO's minibatch updates on one core are most of it.
env_id: suspension_env/QuarterCar-v0
env: {config: quarter_class_c_state}   # configs/envs/quarter_class_c_state.yaml
algorithm: PPO
hyperparameters:
  n_steps: 256
  batch_size: 512
  n_epochs: 10
  learning_rate: 0.0003
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.0
  clip_range: 0.2
net_arch: [64, 64]
activation: tanh
num_envs: 16
timesteps: 1000000
seed: 0
normalize: {observation: true, reward: true}
eval: {frequency: 40960, episodes: 8, seed: 10000, final_policies: [passive, skyhook, lqr], final_episodes: 16, final_seed: 100000}
checkpoint_frequency: 40960
torch_threads: 1
