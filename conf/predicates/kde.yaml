name: kde
params: {}
