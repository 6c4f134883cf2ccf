# The default agent: sedan quarter car, active actuator (+-2.5 kN), sensors observation, ISO 8608
# class C roads at 72 km/h, PPO on 16 native vector envs. `make demo` trains this config.
# Wall clock: over issue 25's one minute on this 2-core machine (benchmarks/training_cost.py prints the shipped runs'
# seconds): 1 M PPO steps; SB3 PPO's minibatch updates on one core are most of it. quarter_active_fast.yaml (FastPPO)
# trains the same task several times faster (docs/performance.md, time to a trained policy).
env_id: suspension_env/QuarterCar-v0
env: {config: quarter_class_c}   # configs/envs/quarter_class_c.yaml {}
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
