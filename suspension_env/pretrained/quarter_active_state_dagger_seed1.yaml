name: quarter_active_state_dagger_seed1
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_class_c_state
algorithm: PPO
policy_base: null
imitation: lqr
timesteps: 327680
status: completed
best_model_timesteps: 65536
training_seconds: 56.9
retrain: python train.py --config configs/train/quarter_active_state_dagger.yaml --seed
  1 --run-dir runs/pretrain/quarter_active_state_dagger_seed1 && python -m agents.pretrained
  runs/pretrain/quarter_active_state_dagger_seed1 quarter_active_state_dagger_seed1
  quarter_active_state_dagger
