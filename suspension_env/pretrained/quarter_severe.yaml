name: quarter_severe
env_id: suspension_env/QuarterCar-v0
env:
  config: quarter_severe
algorithm: ARS
policy_base: lqr
policy_base_kwargs:
  reward:
    tire_load: 18.1016
    travel: 58.1991
    effort: 0.0586999
imitation: null
frame_stack: 1
timesteps: 1024000
status: completed
best_model_timesteps: 49152
training_seconds: 185.7
seeding: independent
retrain: python train.py --config configs/train/quarter_severe_ars.yaml --seed 0 --run-dir
  runs/pretrain/quarter_severe && python -m suspension_env.agents.pretrained runs/pretrain/quarter_severe
  quarter_severe quarter_severe_ars
