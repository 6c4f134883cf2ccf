name: quarter_course
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_course
algorithm: ARS
policy_base: passive
imitation: null
frame_stack: 1
timesteps: 272000
status: completed
best_model_timesteps: 180224
training_seconds: 739.7
seeding: independent
retrain: python train.py --config configs/train/quarter_course_ars.yaml --seed 0 --run-dir
  runs/pretrain/quarter_course && python -m suspension_env.agents.pretrained runs/pretrain/quarter_course
  quarter_course quarter_course_ars
