# Augmented random search (sb3-contrib ARS, Mania et al. 2018; its candidates evaluated as one batch of 32 cars,
# agents/batched_ars.py) of a linear residual on the task's tuned LQR for the quarter_severe task
# (configs/envs/quarter_severe.yaml). policy_base_kwargs: tuned builds the base as the benchmark's reference
# (suspension_env/configs/references/quarter_severe-v1.yaml: tire_load x0.45, travel x7.3, effort x0.59 of the
# reward's weights, 8 % above the textbook LQR), so the residual starts at the bar it is scored against. The
# policy is a linear map of the normalized state in static-deflection coordinates, started at zero (exactly
# that LQR); 16 random directions per iteration, each tried + and - on one episode; the 8 best directions make
# the step (with 8 and 4, two of three seeds peaked after 0.13-0.21 M steps and then fell back towards the LQR:
# too few directions for the episode-to-episode noise of classes D-E).
# reward_over_base: each candidate's return is measured against the base on the same road (shadow car), which
# cancels the road's share of the return.
# Wall clock: over issue 25's one minute on this 2-core machine (benchmarks/training_cost.py prints the shipped runs'
# seconds): 1 M ARS steps (the best checkpoint comes much earlier: the cards' best_model_timesteps); bump stops and
# lift-off sub-step the exact physics, and a shadow car per car (reward_over_base) doubles the stepping.
env_id: suspension_env/QuarterCar-v0
env: {config: quarter_severe}
algorithm: ARS
policy: LinearPolicy
policy_base: lqr
policy_base_kwargs: tuned
reward_over_base: true
hyperparameters: {n_delta: 16, n_top: 8, learning_rate: 0.02, delta_std: 0.02, zero_policy: true, n_eval_episodes: 1}
num_envs: 32
timesteps: 1000000
seed: 0
normalize: {observation: true, reward: false}
eval: {frequency: 16384, episodes: 8, seed: 10000, final_policies: [passive], final_episodes: 0, final_seed: 100000}
checkpoint_frequency: 16384
