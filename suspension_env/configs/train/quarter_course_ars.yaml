# Augmented random search (sb3-contrib ARS) of a linear residual on the passive car for the
# quarter_course task (configs/envs/quarter_course.yaml): passive is the best classical controller on
# this course (the LQR, skyhook and the MPC lose return against it). The policy is a linear map of the
# normalized state in static-deflection coordinates, started at zero (exactly passive); 8 random
# directions per iteration, each tried + and - on one episode, the best 4 make the step; each
# candidate's return is measured against passive on the same road (reward_over_base, shadow car).
env_id: suspension_env/QuarterCar-v0
env: {config: quarter_course}
algorithm: ARS
policy: LinearPolicy
policy_base: passive
reward_over_base: true
hyperparameters: {n_delta: 8, n_top: 4, learning_rate: 0.02, delta_std: 0.02, zero_policy: true, n_eval_episodes: 1}
num_envs: 1
timesteps: 600000
seed: 0
normalize: {observation: true, reward: false}
eval: {frequency: 16384, episodes: 8, seed: 10000, final_policies: [passive], final_episodes: 0, final_seed: 100000}
checkpoint_frequency: 16384
