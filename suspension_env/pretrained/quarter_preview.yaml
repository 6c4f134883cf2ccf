name: quarter_preview
env_id: suspension_env/QuarterCar-v0
env:
  observation:
    mode: sensors
    preview:
    - 0.2
    - 0.4
    - 0.6
    - 0.8
    - 1.0
    - 1.2
    - 1.4
    - 1.6
    - 1.8
    - 2.0
algorithm: PPO
timesteps: 1003520
training_seconds: 226.9
seeding: offset
retrain: python train.py --config configs/train/quarter_preview.yaml --run-dir runs/pretrain/quarter_preview
  && python -m suspension_env.agents.pretrained runs/pretrain/quarter_preview quarter_preview
