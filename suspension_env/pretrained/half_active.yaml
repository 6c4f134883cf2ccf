name: half_active
env_id: suspension_env/HalfCar-v0
env:
  config: half_class_c
algorithm: PPO
timesteps: 3002368
training_seconds: 578.2
seeding: offset
retrain: python train.py --config configs/train/half_active.yaml --run-dir runs/pretrain/half_active
  && python -m suspension_env.agents.pretrained runs/pretrain/half_active half_active
