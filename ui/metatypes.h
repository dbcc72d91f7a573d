#pragma once

// Core types carried by queued signals between the simulation threads and the window.
#include <QMetaType>

#include "control/settings.h"
#include "control/task.h"
#include "phantom/phantom.h"

Q_DECLARE_METATYPE(needlelab::Phantom)
Q_DECLARE_METATYPE(needlelab::Task)
Q_DECLARE_METATYPE(needlelab::ControllerSettings)
