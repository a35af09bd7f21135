/* sim_p2os_cmdtab.c: the emulator's command table (sim_p2os_cmdtab.h).
 * The list and names follow ARIA's ArCommands.h; what a P2DX does with
 * each, the Pioneer 2 operations manual's command table. */
#include "host/simulator/sim_p2os_cmdtab.h"

#include <stddef.h>

static const sim_p2os_cmdinfo table[] = {
    {0, "PULSE", P2C_DONE},           {1, "OPEN", P2C_DONE},
    {2, "CLOSE", P2C_DONE},           {3, "POLLING", P2C_IGNORED},
    {4, "ENABLE", P2C_DONE},          {5, "SETA", P2C_DONE},
    {6, "SETV", P2C_DONE},            {7, "SETO", P2C_DONE},
    {8, "MOVE", P2C_DONE},            {9, "ROTATE", P2C_DONE},
    {10, "SETRV", P2C_DONE},          {11, "VEL", P2C_DONE},
    {12, "HEAD", P2C_DONE},           {13, "DHEAD", P2C_DONE},
    {15, "SAY", P2C_IGNORED},         {17, "JOYINFO", P2C_IGNORED},
    {18, "CONFIG", P2C_IGNORED},      {19, "ENCODER", P2C_IGNORED},
    {20, "SETRVDIR", P2C_IGNORED},    {21, "RVEL", P2C_DONE},
    {22, "DCHEAD", P2C_DONE},         {23, "SETRA", P2C_DONE},
    {26, "IMUREQUEST", P2C_IGNORED},  {28, "SONAR", P2C_DONE},
    {29, "STOP", P2C_DONE},           {30, "DIGOUT", P2C_IGNORED},
    {32, "VEL2", P2C_DONE},           {33, "GRIPPER", P2C_IGNORED},
    {35, "ADSEL", P2C_IGNORED},       {36, "GRIPPERVAL", P2C_IGNORED},
    {37, "GRIPPERPACREQUEST", P2C_IGNORED}, {40, "IOREQUEST", P2C_IGNORED},
    {41, "PTUPOS", P2C_IGNORED},      {42, "TTY2", P2C_IGNORED},
    {43, "GETAUX", P2C_IGNORED},      {44, "BUMPSTALL", P2C_IGNORED},
    {45, "TCM2", P2C_IGNORED},        {47, "JOYDRIVE", P2C_IGNORED},
    {49, "MOVINGBLINK", P2C_IGNORED}, {50, "HOSTBAUD", P2C_IGNORED},
    {51, "AUX1BAUD", P2C_IGNORED},    {52, "AUX2BAUD", P2C_IGNORED},
    {55, "E_STOP", P2C_DONE},         {56, "ESTALL", P2C_IGNORED},
    {58, "GYRO", P2C_IGNORED},        {60, "TTY4", P2C_IGNORED},
    {61, "GETAUX3", P2C_IGNORED},     {62, "BATTERYINFO", P2C_IGNORED},
    {65, "CALCOMP", P2C_IGNORED},     {66, "TTY3", P2C_IGNORED},
    {67, "GETAUX2", P2C_IGNORED},
};

sim_p2os_cmdinfo sim_p2os_cmd_info(uint8_t num)
{
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++) {
        if (table[i].num == num) {
            return table[i];
        }
    }
    sim_p2os_cmdinfo none = {num, NULL, P2C_UNKNOWN};
    return none;
}
