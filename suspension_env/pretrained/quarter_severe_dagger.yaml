name: quarter_severe_dagger
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_severe
train_env: null
algorithm: PPO
policy_base: null
policy_base_kwargs: null
imitation: mpc_rt
imitation_teacher_kwargs:
  lqr_reward:
    tire_load: 8.72956
    travel: 88.0494
    effort: 0.00935194
  horizon: 5
  samples: 48
  noise: 0.834222
  noise_correlation: 0.449688
  temperature: 0.260681
  terminal: 1.44
  terminal_cost: design
frame_stack: 1
timesteps: 327680
status: completed
best_model_timesteps: 262144
training_seconds: 316.6
seeding: independent
retrain: python train.py --config configs/train/quarter_severe_dagger.yaml --seed
  0 --run-dir runs/pretrain/quarter_severe_dagger && python -m suspension_env.agents.pretrained
  runs/pretrain/quarter_severe_dagger quarter_severe_dagger
