name: quarter_active_dagger
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_class_c
algorithm: PPO
policy_base: null
imitation: lqr
frame_stack: 4
timesteps: 327680
status: completed
best_model_timesteps: 65536
training_seconds: 380.2
seeding: independent
retrain: python train.py --config configs/train/quarter_active_dagger.yaml --seed
  0 --run-dir runs/pretrain/quarter_active_dagger && python -m suspension_env.agents.pretrained runs/pretrain/quarter_active_dagger
  quarter_active_dagger
