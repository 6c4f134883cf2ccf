name: quarter_active_state_seed1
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
best_model_timesteps: 901120
training_seconds: 554.6
seeding: independent
retrain: python train.py --config configs/train/quarter_active_state.yaml --seed 1
  --run-dir runs/pretrain/quarter_active_state_seed1 && python -m suspension_env.agents.pretrained
  runs/pretrain/quarter_active_state_seed1 quarter_active_state_seed1 quarter_active_state
