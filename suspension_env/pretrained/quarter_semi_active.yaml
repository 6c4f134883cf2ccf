name: quarter_semi_active
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_semi_active
algorithm: PPO
policy_base: lqr
timesteps: 401408
best_model_timesteps: 65536
training_seconds: 201.8
retrain: python train.py --config configs/train/quarter_semi_active.yaml --seed 0
  --run-dir runs/pretrain/quarter_semi_active && python -m agents.pretrained runs/pretrain/quarter_semi_active
  quarter_semi_active
