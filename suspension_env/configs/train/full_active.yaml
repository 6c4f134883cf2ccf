# Full car (sedan_full), active actuators at all four corners, sensors observation (body accelerations
# and velocities over the corners, four height sensors, wheel accelerations, pitch and roll rate),
# class C at 72 km/h on two coherent tracks; comfort at the seat over the CG plus We pitch and roll.
# Wall clock: over issue 25's one minute on this 2-core machine (benchmarks/training_cost.py prints the shipped runs'
# seconds): 3 M PPO steps on the 7-DOF car; SB3 PPO's minibatch updates on one core are most of it
# (quarter_active_fast.yaml shows the faster FastPPO path on the quarter car).
env_id: suspension_env/FullCar-v0
env: {config: full_class_c}   # configs/envs/full_class_c.yaml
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
log_std_init: -1.0   # start with exploration noise of std 0.37 (in action units)
num_envs: 16
timesteps: 3000000
seed: 0
normalize: {observation: true, reward: true}
eval: {frequency: 40960, episodes: 8, seed: 10000, final_policies: [passive, skyhook, lqr], final_episodes: 16, final_seed: 100000}
checkpoint_frequency: 40960
torch_threads: 1
