# Residual PPO on the quarter_course task (configs/envs/quarter_course.yaml). The action is the passive
# car's plus the policy's (policy_base: passive, the best classical controller on this course: the LQR
# and skyhook lose return against it; the policy starts as passive and sees the state in static-deflection
# coordinates); only the critic learns over the first 64 k steps (critic_warmup), so an untrained
# value function does not push the policy off its base. reward_over_base: the policy is trained on its
# reward minus passive's on the same road (shadow cars; an action-independent term). Small learning
# rate, large batches and a short discount (gamma 0.95, 0.2 s) against the road-driven noise of the
# returns. The course is drawn per episode from the episode's seed (road.events.random in
# configs/envs/quarter_course.yaml). See the README (hard tasks) for what was tried and what it reached.
# Wall clock: no shipped run measures it (benchmarks/training_cost.py lists it without numbers); expect it over a
# minute: 400 k PPO steps on the course, whose events take the exact physics sub-steps.
env_id: suspension_env/QuarterCar-v0
env: {config: quarter_course}
algorithm: PPO
policy_base: passive
reward_over_base: true
critic_warmup: 65536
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
log_std_init: -2.0   # exploration noise of std 0.14 (in action units) around the base controller
num_envs: 16
timesteps: 400000
seed: 0
normalize: {observation: true, reward: true}
eval: {frequency: 32768, episodes: 8, seed: 10000, final_policies: [passive, skyhook, lqr], final_episodes: 0, final_seed: 100000}
checkpoint_frequency: 32768
torch_threads: 1
