uint8 mode
float32 q
float32 dq
float32 tau
float32 Kp
float32 Kd
uint32[3] reserve
