name: quarter_semi_active_seed1
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_semi_active
algorithm: PPO
policy_base: lqr
timesteps: 401408
best_model_timesteps: 32768
training_seconds: 304.6
retrain: python train.py --config configs/train/quarter_semi_active.yaml --seed 1
  --run-dir runs/pretrain/quarter_semi_active_seed1 && python -m agents.pretrained
  runs/pretrain/quarter_semi_active_seed1 quarter_semi_active_seed1 quarter_semi_active
