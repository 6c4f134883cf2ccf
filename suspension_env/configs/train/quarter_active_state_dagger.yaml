# The linear task with the state observation (configs/envs/quarter_class_c_state.yaml), PPO's network trained
# by behaviour cloning of the LQR with DAgger (agents/imitation.py). On this linear car the LQR minimises the
# reward's own cost: it is the optimum for a policy without preview, and imitating it is the shortest way to a
# network that has its comfort and travel (issue 11's travel target). Iteration 0 drives the cars with the
# LQR; each later one with the policy (the LQR's action applied instead with probability beta, halved every
# iteration), every visited state labelled with the LQR's action.
# Wall clock: over issue 25's one minute on this 2-core machine (benchmarks/training_cost.py prints the shipped runs'
# seconds): each DAgger round queries the teacher (the LQR) for every visited observation and refits the policy on the
# growing dataset before PPO's fine-tuning.
env_id: suspension_env/QuarterCar-v0
env: {config: quarter_class_c_state}
algorithm: PPO
imitation:
  teacher: lqr
  iterations: 5
  samples: 65536      # states per iteration (4096 control steps of the 16 envs, 4 episodes each)
  epochs: 20          # passes over the aggregated data after every iteration
  batch_size: 512
  learning_rate: 0.001
  beta: 0.5
timesteps: 327680     # the imitation's 5 x 65536 states: no PPO fine-tuning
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
log_std_init: -3.0   # the stochastic policy's std (0.05 in action units): the imitation fits the mean only
num_envs: 16
seed: 0
normalize: {observation: true, reward: true}
eval: {frequency: 40960, episodes: 8, seed: 10000, final_policies: [passive, skyhook, lqr], final_episodes: 0, final_seed: 100000}
checkpoint_frequency: 40960
torch_threads: 1
