name: quarter_preview_seed1
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_preview
train_env: null
algorithm: PPO
policy_base: null
policy_base_kwargs: null
imitation: null
frame_stack: 1
timesteps: 1003520
status: completed
best_model_timesteps: 696320
training_seconds: 341.7
seeding: independent
retrain: python train.py --config configs/train/quarter_preview.yaml --seed 1 --run-dir
  runs/pretrain/quarter_preview_seed1 && python -m suspension_env.agents.pretrained
  runs/pretrain/quarter_preview_seed1 quarter_preview_seed1 quarter_preview
