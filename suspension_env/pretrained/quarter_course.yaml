name: quarter_course
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_course
algorithm: ARS
policy_base: passive
timesteps: 311296
status: stopped
best_model_timesteps: 262144
training_seconds: null
seeding: offset
retrain: python train.py --config configs/train/quarter_course_ars.yaml --seed 0 --run-dir
  runs/pretrain/quarter_course && python -m agents.pretrained runs/pretrain/quarter_course
  quarter_course quarter_course_ars
