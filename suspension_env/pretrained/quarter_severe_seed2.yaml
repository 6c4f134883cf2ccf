name: quarter_severe_seed2
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_severe
algorithm: PPO
policy_base: lqr
timesteps: 303104
best_model_timesteps: 32768
training_seconds: 243.2
retrain: python train.py --config configs/train/quarter_severe.yaml --seed 2 --run-dir
  runs/pretrain/quarter_severe_seed2 && python -m agents.pretrained runs/pretrain/quarter_severe_seed2
  quarter_severe_seed2
