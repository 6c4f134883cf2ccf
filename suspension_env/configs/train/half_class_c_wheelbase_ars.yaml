# Augmented random search (sb3-contrib ARS; its candidates evaluated as one batch of 32 cars,
# agents/batched_ars.py) of a linear residual on the task's tuned wheelbase LQR for the half_class_c task
# (configs/envs/half_class_c.yaml). The base is the memory class's bar: the preview LQR fed the front wheel's
# recorded road as the rear wheel's preview (controllers/wheelbase.py), its design the benchmark's tuned one
# (policy_base_kwargs: tuned, suspension_env/configs/references/half_class_c-v1.yaml). Its road memory is the
# base's recurrent state, kept per car by the training wrapper (agents/residual.py), so the combined policy
# has memory. The residual is a linear map of the normalized state observation (what the base reads), in
# static-deflection coordinates, started at zero (exactly the base); 16 random directions per iteration, each
# tried + and - on one episode, the 8 best make the step; the step (learning_rate 0.005, delta_std 0.01) is
# the smaller one that kept quarter_severe's residual near its best in a sweep of 12 trials (the textbook
# 0.02 drifted below its base after 0.13 M steps).
# reward_over_base: each candidate's return is measured against the base on the same road (shadow cars).
# On a linear car over a random road with this cost the base is the optimal linear controller for its
# information, so the residual can only gain where the model is not linear-quadratic (the per-step
# comfort sampling, the actuator's clipping): expect a tie, not a margin.
# Wall clock: over issue 25's one minute on this 2-core machine (benchmarks/training_cost.py prints the shipped runs'
# seconds): 512 k ARS steps with the wheelbase LQR as base (a road memory per car) and a shadow car per car
# (reward_over_base): two cars stepped per training step.
env_id: suspension_env/HalfCar-v0
env: {config: half_class_c, observation: {mode: state}}
algorithm: ARS
policy: LinearPolicy
policy_base: lqr_wheelbase
policy_base_kwargs: tuned
reward_over_base: true
hyperparameters: {n_delta: 16, n_top: 8, learning_rate: 0.005, delta_std: 0.01, zero_policy: true, n_eval_episodes: 1}
num_envs: 32
timesteps: 500000
seed: 0
normalize: {observation: true, reward: false}
eval: {frequency: 32768, episodes: 8, seed: 10000, final_policies: [passive], final_episodes: 0, final_seed: 100000}
checkpoint_frequency: 32768
