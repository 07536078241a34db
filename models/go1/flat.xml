<!-- flat scene, one model for planner and plant: the physics options come from the config
     (model.planner_solver, model.plant_solver; see configs/walk_one_model.yaml). -->
<mujoco model="go1_flat">
  <include file="go1.xml"/>
  <include file="flat_world.xml"/>
</mujoco>
