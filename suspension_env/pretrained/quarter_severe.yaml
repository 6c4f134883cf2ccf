name: quarter_severe
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_severe
algorithm: ARS
policy_base: lqr
timesteps: 262144
status: stopped
best_model_timesteps: 196608
training_seconds: null
retrain: python train.py --config configs/train/quarter_severe_ars.yaml --seed 0 --run-dir
  runs/pretrain/quarter_severe && python -m agents.pretrained runs/pretrain/quarter_severe
  quarter_severe
