name: quarter_semi_active_seed2
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_semi_active
algorithm: PPO
policy_base: lqr
timesteps: 401408
best_model_timesteps: 65536
training_seconds: 300.4
retrain: python train.py --config configs/train/quarter_semi_active.yaml --seed 2
  --run-dir runs/pretrain/quarter_semi_active_seed2 && python -m agents.pretrained
  runs/pretrain/quarter_semi_active_seed2 quarter_semi_active_seed2 quarter_semi_active
