# The default agent's task (configs/envs/quarter_class_c.yaml) with PPO at the env's speed (issue 25):
# FastPPO (agents/fast_ppo.py: SB3's PPO, its rollout one batch of cars; the saved model is an SB3 PPO zip).
# What differs from configs/train/quarter_active.yaml (SB3's PPO on 16 cars), and why:
# - 64 cars x 128 steps a rollout (8192 samples, 2x the shipped config's), 5 epochs of minibatches of 1024
#   (40 gradient steps a rollout against 80 of 512): the update is most of the time, and its cost is the
#   samples times the epochs (5 passes over the data per env step against 10). Wider batches of cars
#   (256 x 32, 128 x 64) were cheaper a step but needed more steps to the same return.
# - log_std_init -1 (an action std of 0.37 of the +-2.5 kN, against 1): at std 1 every PPO here (the shipped
#   settings too) first drops to twice passive's cost, the actuator saturated half the time, and climbs back
#   after 300-900 k steps; at 0.37 it improves from the first rollout (at 0.14 it learns slower).
# - relu: torch's tanh costs 25x its relu on this machine (4.2 against 0.15 ms for 4096 x 64), more than the
#   matrix product it follows.
# - the periodic evaluation every 131072 steps, the checkpoints every 32768 (the time to a return is read
#   off the checkpoints).
# On the evaluation seeds (10000..10015) seed 0 matched the shipped quarter_active's return (-2646.7) at 262 k
# steps and was within 0.5 % of it from there to 655 k, still rising: timesteps 1 M. The update is most of
# the time (on 2 shared cores, load 3: rollout 33 k steps/s, update 23 k steps/s); benchmarks/time_to_policy.py
# (a) measures the time to the shipped model's held-out return against the shipped config.
# Tried against these settings for issue 25's 20 s (benchmarks/time_to_policy_variants.json: seed 0, 786 k steps
# each, timed on the evaluation episodes 10000.. x 16 to the shipped model's -2646.7 there; load 7-10, so read
# the CPU, not the wall clock). These settings reached it at 262 k steps, 76 CPU us a step (update 47, rollout 29:
# the 64-car policy forward is 13 of it). 256 cars x 64 steps, 3 epochs of 4096 cost 26 CPU us a step but did not
# reach it (best -2733.4; at learning rate 1e-3, -2655.4); 256 x 64, 4 epochs of 2048, learning rate 6e-4 reached
# it at 491 k steps at 47 CPU us a step (the same CPU to the target); 1024 x 16, 3 epochs of 4096, learning rate
# 1e-3 did not (-2673.4). The target is about where these settings level off: fewer updates a step cost more
# steps than they save. Training on the road bank (train_env: {road: {synthesis: bank}}) saves one reset of 64
# cars per 1000 steps, about 1 % of a step's CPU; its seed-0 run did not reach the target by 647 k steps (best
# -2654.1): not set.
# Wall clock: no shipped run measures it (benchmarks/training_cost.py lists it without numbers); expect it over a
# minute: 1 M FastPPO steps (the time-to-target runs reach their target after about 80 s, docs/performance.md).
env_id: suspension_env/QuarterCar-v0
env: {config: quarter_class_c}   # configs/envs/quarter_class_c.yaml
algorithm: FastPPO
hyperparameters:
  n_steps: 128
  batch_size: 1024
  n_epochs: 5
  learning_rate: 0.0003
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.0
  clip_range: 0.2
net_arch: [64, 64]
activation: relu
log_std_init: -1.0
num_envs: 64
timesteps: 1048576
seed: 0
normalize: {observation: true, reward: true}
eval: {frequency: 131072, episodes: 8, seed: 10000, final_policies: [passive, skyhook, lqr], final_episodes: 16, final_seed: 100000}
checkpoint_frequency: 32768
torch_threads: 1
