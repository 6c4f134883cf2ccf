name: full_class_c_wheelbase_seed1
env_id: suspension_env/FullCar-v0
env:
  config: full_class_c
  observation:
    mode: state
algorithm: ARS
policy_base: lqr_wheelbase
policy_base_kwargs:
  reward:
    tire_load: 3.075
    travel: 4.47421
    effort: 0.0745257
imitation: null
frame_stack: 1
timesteps: 512000
status: completed
best_model_timesteps: 196608
training_seconds: 226.1
seeding: independent
retrain: python train.py --config configs/train/full_class_c_wheelbase_ars.yaml --seed
  1 --run-dir runs/pretrain/full_class_c_wheelbase_seed1 && python -m suspension_env.agents.pretrained
  runs/pretrain/full_class_c_wheelbase_seed1 full_class_c_wheelbase_seed1 full_class_c_wheelbase_ars
