name: full_active_seed2
env_id: suspension_env/FullCar-v0
env:
  config: full_class_c
train_env: null
algorithm: PPO
policy_base: null
policy_base_kwargs: null
imitation: null
frame_stack: 1
timesteps: 3002368
status: completed
best_model_timesteps: 860160
training_seconds: 883.9
seeding: independent
retrain: python train.py --config configs/train/full_active.yaml --seed 2 --run-dir
  runs/pretrain/full_active_seed2 && python -m suspension_env.agents.pretrained runs/pretrain/full_active_seed2
  full_active_seed2 full_active
