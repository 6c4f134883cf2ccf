name: quarter_course_dagger_seed1
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_course
train_env: null
algorithm: PPO
policy_base: null
policy_base_kwargs: null
imitation: mpc_rt
imitation_teacher_kwargs: tuned
frame_stack: 1
timesteps: 327680
status: completed
best_model_timesteps: 196608
training_seconds: 184.7
seeding: independent
retrain: python train.py --config configs/train/quarter_course_dagger.yaml --seed
  1 --run-dir runs/pretrain/quarter_course_dagger_seed1 && python -m suspension_env.agents.pretrained
  runs/pretrain/quarter_course_dagger_seed1 quarter_course_dagger_seed1 quarter_course_dagger
