name: full_class_c_wheelbase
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
best_model_timesteps: 327680
training_seconds: 160.9
seeding: independent
retrain: python train.py --config configs/train/full_class_c_wheelbase_ars.yaml --seed
  0 --run-dir runs/pretrain/full_class_c_wheelbase && python -m suspension_env.agents.pretrained
  runs/pretrain/full_class_c_wheelbase full_class_c_wheelbase full_class_c_wheelbase_ars
