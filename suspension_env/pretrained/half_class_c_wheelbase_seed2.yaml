name: half_class_c_wheelbase_seed2
env_id: suspension_env/HalfCar-v0
env:
  config: half_class_c
  observation:
    mode: state
algorithm: ARS
policy_base: lqr_wheelbase
policy_base_kwargs:
  reward:
    tire_load: 5.12195
    travel: 1.62698
    effort: 0.0578704
imitation: null
frame_stack: 1
timesteps: 512000
status: completed
best_model_timesteps: 425984
training_seconds: 105.1
seeding: independent
retrain: python train.py --config configs/train/half_class_c_wheelbase_ars.yaml --seed
  2 --run-dir runs/pretrain/half_class_c_wheelbase_seed2 && python -m suspension_env.agents.pretrained
  runs/pretrain/half_class_c_wheelbase_seed2 half_class_c_wheelbase_seed2 half_class_c_wheelbase_ars
