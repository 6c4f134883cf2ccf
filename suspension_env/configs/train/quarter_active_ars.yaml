# Augmented random search (sb3-contrib ARS) of a linear policy on the default task's sensors observation
# (configs/envs/quarter_class_c.yaml: body-point acceleration and velocity, travel and its rate, wheel
# acceleration): the best memoryless linear output feedback ARS finds, as a residual on passive (started at
# zero force); 16 random directions per iteration, each tried + and - on one episode, the 8 best make the
# step, each return measured against passive on the same road (reward_over_base).
# Wall clock: within issue 25's minute on this 2-core machine: 1 M steps took 39 s at a load average of 13 (its
# periodic evaluations included); it reaches the shipped PPO policy's held-out return after 96-160 k steps, 5-6 s
# from launch on the quiet machine (benchmarks/time_to_policy.py, case (a); docs/performance.md).
env_id: suspension_env/QuarterCar-v0
env: {config: quarter_class_c}
algorithm: ARS
policy: LinearPolicy
policy_base: passive
reward_over_base: true
hyperparameters: {n_delta: 16, n_top: 8, learning_rate: 0.02, delta_std: 0.02, zero_policy: true, n_eval_episodes: 1}
num_envs: 32
timesteps: 1000000
seed: 0
normalize: {observation: true, reward: false}
eval: {frequency: 16384, episodes: 8, seed: 10000, final_policies: [passive], final_episodes: 0, final_seed: 100000}
checkpoint_frequency: 16384
