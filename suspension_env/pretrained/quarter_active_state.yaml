name: quarter_active_state
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_class_c_state
algorithm: PPO
policy_base: null
policy_base_kwargs: null
imitation: null
frame_stack: 1
timesteps: 1003520
status: completed
best_model_timesteps: 983040
training_seconds: 541.4
seeding: independent
retrain: python train.py --config configs/train/quarter_active_state.yaml --seed 0
  --run-dir runs/pretrain/quarter_active_state && python -m suspension_env.agents.pretrained runs/pretrain/quarter_active_state
  quarter_active_state
