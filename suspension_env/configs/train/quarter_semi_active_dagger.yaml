# An amortised lookahead on the quarter_semi_active task (configs/envs/quarter_semi_active.yaml): the PPO policy is
# trained by behaviour cloning of the lookahead controller (suspension_env/controllers/lookahead.py: one control
# period of the env's own step over a grid of damper commands, scored by the LQR's cost-to-go; ~2 ms per call
# for 16 envs) with DAgger (agents/imitation.py), and needs no controller at run time. Iteration 0 drives the
# cars with the lookahead; each later one with the policy (the lookahead's action applied instead with
# probability beta, halved every iteration), every visited state labelled with the lookahead's action; the
# policy's mean is refitted (MSE) on all the data after every iteration and evaluated like PPO's periodic
# evaluation (best model, learning curve at the states collected so far). The observation statistics
# (VecNormalize) are those of iteration 0's states.
# Wall clock: over issue 25's one minute on this 2-core machine (benchmarks/training_cost.py prints the shipped runs'
# seconds): each DAgger round queries the teacher, the lookahead, which probes the model over its grid for every car
# and step, and refits the policy on the growing dataset.
env_id: suspension_env/QuarterCar-v0
env: {config: quarter_semi_active}
algorithm: PPO
imitation:
  teacher: lookahead
  iterations: 5
  samples: 65536      # states per iteration (4096 control steps of the 16 envs, 4 episodes each)
  epochs: 20          # passes over the aggregated data after every iteration
  batch_size: 512
  learning_rate: 0.001
  beta: 0.5
# timesteps counts the imitation's 5 x 65536 states: nothing is left for PPO (raise it to fine-tune with PPO
# from the imitated policy; the hyperparameters below are then those of the residual config, and critic_warmup
# should cover the steps the value function needs to learn the imitated policy's returns).
timesteps: 327680
hyperparameters:
  n_steps: 512
  batch_size: 2048
  n_epochs: 5
  learning_rate: 0.0001
  gamma: 0.95
  gae_lambda: 0.9
  ent_coef: 0.0
  clip_range: 0.2
net_arch: [64, 64]
activation: tanh
log_std_init: -3.0   # the stochastic policy's std (0.05 in action units): the imitation fits the mean only
num_envs: 16
seed: 0
normalize: {observation: true, reward: true}
# the periodic evaluation runs after every imitation iteration (frequency applies to PPO fine-tuning only)
eval: {frequency: 32768, episodes: 8, seed: 10000, final_policies: [passive, skyhook, lqr, lookahead], final_episodes: 0, final_seed: 100000}
checkpoint_frequency: 32768
torch_threads: 1
