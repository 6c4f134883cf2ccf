name: quarter_severe_seed1
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_severe
algorithm: PPO
policy_base: lqr
timesteps: 303104
best_model_timesteps: 131072
training_seconds: 292.6
retrain: python train.py --config configs/train/quarter_severe.yaml --seed 1 --run-dir
  runs/pretrain/quarter_severe_seed1 && python -m agents.pretrained runs/pretrain/quarter_severe_seed1
  quarter_severe_seed1
