/* The viewer panel's environment section (env_panel.c). */
#ifndef NACRE_VIEW_ENV_PANEL_H
#define NACRE_VIEW_ENV_PANEL_H

#include "env_state.h"

/* The installed HDRIs (and a dropped one), intensity and rotation; true when the frame changed. */
bool view_env_panel(view_env *e);

#endif
