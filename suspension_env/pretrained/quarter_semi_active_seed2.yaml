name: quarter_semi_active_seed2
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_semi_active
algorithm: PPO
policy_base: null
imitation: lookahead
frame_stack: 1
timesteps: 327680
status: completed
best_model_timesteps: 327680
training_seconds: 827.7
seeding: independent
retrain: python train.py --config configs/train/quarter_semi_active_dagger.yaml --seed
  2 --run-dir runs/pretrain/quarter_semi_active_seed2 && python -m suspension_env.agents.pretrained
  runs/pretrain/quarter_semi_active_seed2 quarter_semi_active_seed2 quarter_semi_active_dagger
