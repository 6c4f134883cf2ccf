name: quarter_active_dagger_seed1
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_class_c
algorithm: PPO
policy_base: null
imitation: lqr
frame_stack: 4
timesteps: 327680
status: completed
best_model_timesteps: 131072
training_seconds: 510.1
seeding: independent
retrain: python train.py --config configs/train/quarter_active_dagger.yaml --seed
  1 --run-dir runs/pretrain/quarter_active_dagger_seed1 && python -m suspension_env.agents.pretrained
  runs/pretrain/quarter_active_dagger_seed1 quarter_active_dagger_seed1 quarter_active_dagger
