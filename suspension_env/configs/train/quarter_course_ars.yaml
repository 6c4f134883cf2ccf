# Augmented random search (sb3-contrib ARS) of a linear residual on the passive car for the
# quarter_course task (configs/envs/quarter_course.yaml). Passive was the best classical controller on the course
# this config was written for (an earlier, fixed course); on quarter_course-v1 the tuned LQR and mpc_rt beat it
# (docs/leaderboard/leaderboard.md). The policy is a linear map of the
# normalized state in static-deflection coordinates, started at zero (exactly passive); 8 random
# directions per iteration, each tried + and - on one episode, the best 4 make the step; each
# candidate's return is measured against passive on the same road (reward_over_base, shadow car).
# The course (its events' number, types, order, sizes and positions) is drawn per episode from the episode's
# seed (road.events.random in configs/envs/quarter_course.yaml), so the policy cannot learn one course by heart;
# its evaluation seeds (10000.., 100000..) stay out of the held-out block 9000000..9999999.
# Wall clock: over issue 25's one minute on this 2-core machine (benchmarks/training_cost.py prints the shipped runs'
# seconds): the course's bumps, potholes and steps reach the bump stops and lift the tire, and those periods take the
# exact physics sub-steps instead of the one-matrix path; a shadow car per car (reward_over_base) doubles that.
env_id: suspension_env/QuarterCar-v0
env: {config: quarter_course}
algorithm: ARS
policy: LinearPolicy
policy_base: passive
reward_over_base: true
hyperparameters: {n_delta: 8, n_top: 4, learning_rate: 0.02, delta_std: 0.02, zero_policy: true, n_eval_episodes: 1}
num_envs: 16
timesteps: 262144   # 16 evaluations; 600 k took about 30 min on this machine (2 shared cores)
seed: 0
normalize: {observation: true, reward: false}
eval: {frequency: 16384, episodes: 8, seed: 10000, final_policies: [passive], final_episodes: 0, final_seed: 100000}
checkpoint_frequency: 16384
