name: quarter_active_state
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_class_c_state
algorithm: PPO
policy_base: null
timesteps: 1003520
status: completed
best_model_timesteps: 491520
training_seconds: 162.0
seeding: offset
retrain: python train.py --config configs/train/quarter_active_state.yaml --seed 0
  --run-dir runs/pretrain/quarter_active_state && python -m agents.pretrained runs/pretrain/quarter_active_state
  quarter_active_state
