name: full_active
env_id: suspension_env/FullCar-v0
env:
  config: full_class_c
algorithm: PPO
timesteps: 3002368
training_seconds: 341.7
seeding: offset
retrain: python train.py --config configs/train/full_active.yaml --run-dir runs/pretrain/full_active
  && python -m suspension_env.agents.pretrained runs/pretrain/full_active full_active
