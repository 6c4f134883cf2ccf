# Augmented random search (sb3-contrib ARS, Mania et al. 2018) of a linear residual on the saturated
# LQR for the quarter_severe task (configs/envs/quarter_severe.yaml): the policy is a linear map of the
# normalized state in static-deflection coordinates, started at zero (exactly the LQR); 16 random
# directions per iteration, each tried + and - on one episode; the 8 best directions make the step (with 8
# and 4, two of three seeds peaked after 0.13-0.21 M steps and then fell back towards the LQR: too few
# directions for the episode-to-episode noise of classes D-E).
# reward_over_base: each candidate's return is measured against the LQR on the same road (shadow car),
# which cancels the road's share of the return. The re-weighted LQRs show the headroom: a travel weight
# 3 to 10 times the reward's raises the LQR's return by 6-8 % on this task.
env_id: suspension_env/QuarterCar-v0
env: {config: quarter_severe}
algorithm: ARS
policy: LinearPolicy
policy_base: lqr
reward_over_base: true
hyperparameters: {n_delta: 16, n_top: 8, learning_rate: 0.02, delta_std: 0.02, zero_policy: true, n_eval_episodes: 1}
num_envs: 32
timesteps: 1000000
seed: 0
normalize: {observation: true, reward: false}
eval: {frequency: 16384, episodes: 8, seed: 10000, final_policies: [passive], final_episodes: 0, final_seed: 100000}
checkpoint_frequency: 16384
