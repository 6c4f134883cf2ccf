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
  horizon: 4
  lqr_reward:
    effort: 0.0070848
    tire_load: 9.60252
    travel: 85.9019
  noise: 0.917644
  noise_correlation: 0.61
  samples: 48
  temperature: 0.273715
  terminal: 1.44
  terminal_cost: design
frame_stack: 1
timesteps: 327680
status: completed
best_model_timesteps: 131072
training_seconds: 345.0
seeding: independent
retrain: python train.py --config configs/train/quarter_severe_dagger.yaml --seed
  0 --run-dir runs/pretrain/quarter_severe_dagger && python -m suspension_env.agents.pretrained
  runs/pretrain/quarter_severe_dagger quarter_severe_dagger
