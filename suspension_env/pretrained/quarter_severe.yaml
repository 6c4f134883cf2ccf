name: quarter_severe
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_severe
algorithm: PPO
policy_base: lqr
timesteps: 303104
best_model_timesteps: 229376
training_seconds: 283.7
retrain: python train.py --config configs/train/quarter_severe.yaml --seed 0 --run-dir
  runs/pretrain/quarter_severe && python -m agents.pretrained runs/pretrain/quarter_severe
  quarter_severe
