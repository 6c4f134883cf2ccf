name: quarter_active
env_id: suspension_env/QuarterCar-v0
env: {}
algorithm: PPO
timesteps: 1003520
training_seconds: 116.4
seeding: offset
retrain: python train.py --config configs/train/quarter_active.yaml --run-dir runs/pretrain/quarter_active
  && python -m suspension_env.agents.pretrained runs/pretrain/quarter_active quarter_active
