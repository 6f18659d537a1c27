/* A user capacity header for test_user_config (-DGOOD_USER_CONFIG=user_cfg.h). */
#define GOOD_MAX_CAMERAS 2
#define GOOD_MAX_BOXES_3D 16
#define GOOD_MAX_BOXES_2D 8
