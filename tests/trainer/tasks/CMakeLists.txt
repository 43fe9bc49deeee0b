hndp_add_gtest(NAME trainer_tasks_test SOURCES tabletop_tasks_test.cpp render_test.cpp
               LIBS hndp::trainer LABELS trainer)
