# The ride model and its analyses: three libraries, one program (issue 12).
#   sim/model  libsnowride-sim-model  the 9-DOF model, vehicles, runs (seed ch. 3)
#   sim/modal  libsnowride-sim-modal  static, modes, impulse, sine (seed §4.2-4.3)
#   sim/doe    libsnowride-sim-doe    designs, studies, analysis, descent (ch. 5)
# modal and doe use the model; the model knows neither.
add_subdirectory(model)
add_subdirectory(modal)
add_subdirectory(doe)

foreach(part MODEL MODAL DOE)
  get_property(SR_SIM_${part}_COMMANDS GLOBAL PROPERTY SR_SIM_${part}_COMMANDS)
  get_property(SR_SIM_${part}_DIR GLOBAL PROPERTY SR_SIM_${part}_DIR)
endforeach()

snowride_program(sim main.c ${SR_SIM_MODEL_COMMANDS} ${SR_SIM_MODAL_COMMANDS} ${SR_SIM_DOE_COMMANDS}
                 LIBS snowride-sim-model snowride-sim-modal snowride-sim-doe)
target_include_directories(prog-sim PRIVATE ${SR_SIM_MODEL_DIR} ${SR_SIM_MODAL_DIR} ${SR_SIM_DOE_DIR})
