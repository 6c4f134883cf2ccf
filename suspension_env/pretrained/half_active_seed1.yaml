name: half_active_seed1
env_id: suspension_env/HalfCar-v0
env:
  config: half_class_c
train_env: null
algorithm: PPO
policy_base: null
policy_base_kwargs: null
imitation: null
frame_stack: 1
timesteps: 3002368
status: completed
best_model_timesteps: 409600
training_seconds: 1042.6
seeding: independent
retrain: python train.py --config configs/train/half_active.yaml --seed 1 --run-dir
  runs/pretrain/half_active_seed1 && python -m suspension_env.agents.pretrained runs/pretrain/half_active_seed1
  half_active_seed1 half_active
