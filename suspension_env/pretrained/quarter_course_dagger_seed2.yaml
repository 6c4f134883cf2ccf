name: quarter_course_dagger_seed2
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
best_model_timesteps: 327680
training_seconds: 107.1
seeding: independent
retrain: python train.py --config configs/train/quarter_course_dagger.yaml --seed
  2 --run-dir runs/pretrain/quarter_course_dagger_seed2 && python -m suspension_env.agents.pretrained
  runs/pretrain/quarter_course_dagger_seed2 quarter_course_dagger_seed2 quarter_course_dagger
