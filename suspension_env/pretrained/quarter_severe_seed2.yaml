name: quarter_severe_seed2
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_severe
algorithm: ARS
policy_base: lqr
timesteps: 1024000
status: completed
best_model_timesteps: 278528
training_seconds: 499.4
seeding: offset
retrain: python train.py --config configs/train/quarter_severe_ars.yaml --seed 2 --run-dir
  runs/pretrain/quarter_severe_seed2 && python -m agents.pretrained runs/pretrain/quarter_severe_seed2
  quarter_severe_seed2 quarter_severe_ars
