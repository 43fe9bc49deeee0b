hndp_add_gtest(NAME trainer_tasks_test SOURCES tabletop_tasks_test.cpp render_test.cpp
                                rate_limit_check_test.cpp task_registry_test.cpp
               LIBS hndp::trainer LABELS trainer)
