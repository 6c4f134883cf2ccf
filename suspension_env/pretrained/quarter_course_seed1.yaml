name: quarter_course_seed1
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_course
algorithm: ARS
policy_base: passive
timesteps: 311296
status: stopped
best_model_timesteps: 49152
training_seconds: null
seeding: offset
retrain: python train.py --config configs/train/quarter_course_ars.yaml --seed 1 --run-dir
  runs/pretrain/quarter_course_seed1 && python -m agents.pretrained runs/pretrain/quarter_course_seed1
  quarter_course_seed1 quarter_course_ars
