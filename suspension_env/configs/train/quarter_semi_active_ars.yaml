# Augmented random search (sb3-contrib ARS) of a linear residual on the clipped LQR for the semi-active
# task (configs/envs/quarter_semi_active.yaml), as configs/train/quarter_severe_ars.yaml does for the severe
# one: the residual is added to the damping command, so the policy is clip(LQR's clipped damping + W s), a
# family the re-weighted clipped LQRs do not span; started at zero (exactly the clipped LQR), 8 random
# directions of one episode each, the 4 best make the step, each return measured against the clipped LQR on
# the same road (reward_over_base).
# Wall clock: no shipped run measures it (benchmarks/training_cost.py lists it without numbers); expect it over a
# minute: 1 M ARS steps of the semi-active car, which takes the exact physics sub-steps.
env_id: suspension_env/QuarterCar-v0
env: {config: quarter_semi_active}
algorithm: ARS
policy: LinearPolicy
policy_base: lqr
reward_over_base: true
hyperparameters: {n_delta: 8, n_top: 4, learning_rate: 0.02, delta_std: 0.02, zero_policy: true, n_eval_episodes: 1}
num_envs: 16
timesteps: 1000000
seed: 0
normalize: {observation: true, reward: false}
eval: {frequency: 16384, episodes: 8, seed: 10000, final_policies: [passive], final_episodes: 0, final_seed: 100000}
checkpoint_frequency: 16384
