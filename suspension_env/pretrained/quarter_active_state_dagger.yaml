name: quarter_active_state_dagger
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_class_c_state
algorithm: PPO
policy_base: null
imitation: lqr
frame_stack: 1
timesteps: 327680
status: completed
best_model_timesteps: 327680
training_seconds: 635.3
seeding: independent
retrain: python train.py --config configs/train/quarter_active_state_dagger.yaml --seed
  0 --run-dir runs/pretrain/quarter_active_state_dagger && python -m suspension_env.agents.pretrained
  runs/pretrain/quarter_active_state_dagger quarter_active_state_dagger
