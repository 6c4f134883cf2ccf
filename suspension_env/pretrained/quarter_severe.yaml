name: quarter_severe
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_severe
algorithm: ARS
policy_base: lqr
timesteps: 1024000
status: completed
best_model_timesteps: 540672
training_seconds: 590.5
seeding: offset
retrain: python train.py --config configs/train/quarter_severe_ars.yaml --seed 0 --run-dir
  runs/pretrain/quarter_severe && python -m agents.pretrained runs/pretrain/quarter_severe
  quarter_severe quarter_severe_ars
