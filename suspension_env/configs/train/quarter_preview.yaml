# Quarter car, active actuator, sensors plus road preview: the road height 0.2 .. 2.0 m ahead of the
# wheel (10 points), class C at 72 km/h. Compare with the preview LQR (2 m).
# Wall clock: over issue 25's one minute on this 2-core machine (benchmarks/training_cost.py prints the shipped runs'
# seconds): 1 M PPO steps with the preview heights in the observation; SB3 PPO's minibatch updates on one core are
# most of it.
env_id: suspension_env/QuarterCar-v0
env: {config: quarter_preview}   # configs/envs/quarter_preview.yaml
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
eval: {frequency: 40960, episodes: 8, seed: 10000, final_policies: [passive, skyhook, lqr, lqr_preview], final_episodes: 16, final_seed: 100000}
checkpoint_frequency: 40960
torch_threads: 1
