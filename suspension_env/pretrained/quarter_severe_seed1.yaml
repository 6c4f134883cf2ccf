name: quarter_severe_seed1
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_severe
algorithm: ARS
policy_base: lqr
timesteps: 1024000
status: completed
best_model_timesteps: 458752
training_seconds: 553.6
seeding: offset
retrain: python train.py --config configs/train/quarter_severe_ars.yaml --seed 1 --run-dir
  runs/pretrain/quarter_severe_seed1 && python -m agents.pretrained runs/pretrain/quarter_severe_seed1
  quarter_severe_seed1 quarter_severe_ars
