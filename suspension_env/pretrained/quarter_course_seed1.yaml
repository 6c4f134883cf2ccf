name: quarter_course_seed1
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_course
algorithm: ARS
policy_base: passive
imitation: null
frame_stack: 1
timesteps: 272000
status: completed
best_model_timesteps: 212992
training_seconds: 709.5
seeding: independent
retrain: python train.py --config configs/train/quarter_course_ars.yaml --seed 1 --run-dir
  runs/pretrain/quarter_course_seed1 && python -m suspension_env.agents.pretrained runs/pretrain/quarter_course_seed1
  quarter_course_seed1 quarter_course_ars
